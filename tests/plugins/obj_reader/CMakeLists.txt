# The OBJ reader's logic, tested directly through its core library.
rigcook_add_test(NAME obj_reader_test SOURCES read_obj_test.cpp LIBRARIES rigcook_obj_reader_core)
