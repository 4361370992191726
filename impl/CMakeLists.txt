rlrepro_add_subdirs()
