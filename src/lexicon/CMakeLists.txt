add_library(handshape_lexicon
  handshape_metric.cpp
  lexicon.cpp
  lexicon_exchange.cpp
  migrations.cpp
  sqlite_util.cpp
)
add_library(handshape::lexicon ALIAS handshape_lexicon)
target_link_libraries(handshape_lexicon PUBLIC handshape::handshape PRIVATE SQLite::SQLite3)
handshape_set_warnings(handshape_lexicon)
