hion_add_test(hamiltonian_test hion::ocp)
hion_add_test(direct_transcription_test hion::ocp)
