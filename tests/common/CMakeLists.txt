legd_add_test(test_logging SOURCES logging_test.cpp LIBS legd::common)
legd_add_test(test_cli SOURCES cli_test.cpp LIBS legd::cli)
