# Fingerspelling and its transition planner (src/animation, docs/animation.md).
handshape_add_test(animation_test fingerspelling_test.cpp transition_planner_test.cpp
                   letter_movements_test.cpp)
# Every ordered pair of letters A-Z, planned and straight, at 60 fps: no
# planned frame penetrates (the report of docs/animation.md). Labelled
# animation_pairs: it spells 676 words twice (about 1-2 s).
handshape_add_test(animation_pairs_test letter_pairs_test.cpp
                   PROPERTIES LABELS animation_pairs TIMEOUT 120)
