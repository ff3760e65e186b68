# hion::system_checks (checks/): the checks every system gets, on every system this build knows.
set_property(DIRECTORY PROPERTY LABELS checks)  # ctest -L checks (tests/README.md)
hion_add_test(system_checks_test hion::system_checks hion::model)
