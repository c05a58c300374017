# dlc_storage: files that survive a crash: atomic and durable writes, slotted files, folder locks.
dlc_add_library(dlc_storage LAYER storage
  SOURCES durable_file.cc folder_lock.cc slotted_file.cc
  DEPS dlc_common)
