# The handshape library: geometry checks, name resolution, the data, the solver.
handshape_add_test(library_test
  collision_test.cpp contacts_test.cpp distance_test.cpp classification_test.cpp
  library_entry_test.cpp handshape_library_test.cpp validity_test.cpp library_report_test.cpp
  library_data_test.cpp)
handshape_add_test(contact_solver_test contact_solver_test.cpp LIBS handshape::contact_solver)
