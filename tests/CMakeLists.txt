# End-to-end tests of the fls3d binary.
