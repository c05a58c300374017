# dlc_storage: files that survive a crash: atomic and durable writes, slotted files, folder locks,
# and the one record format of the files dlc keeps (agent files, journal blocks, key files).
dlc_add_library(dlc_storage LAYER storage
  SOURCES durable_file.cc folder_lock.cc record_format.cc slotted_file.cc
  DEPS dlc_common)
