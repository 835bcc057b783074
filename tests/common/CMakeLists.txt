legd_add_test(test_logging SOURCES logging_test.cpp LIBS legd::common)
