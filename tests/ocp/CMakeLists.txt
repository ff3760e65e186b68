# hion::ocp (ocp/): the Hamiltonian's gradients and the direct-transcription oracle.
set_property(DIRECTORY PROPERTY LABELS ocp)  # ctest -L ocp (tests/README.md)
hion_add_test(hamiltonian_test hion::ocp)
hion_add_test(direct_transcription_test hion::ocp)
hion_add_test(transcription_oracles_test hion::ocp)
