# The field runtime (allocation-free model loading and design sampling) lands with the
# runtime issue; it will depend only on FlatBuffers and shared/.
add_subdirectory(can)
add_subdirectory(cli)
