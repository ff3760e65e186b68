hion_add_test(json_io_test hion::model GTest::gmock)
