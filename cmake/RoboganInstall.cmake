# cmake --install: the programs in bin, the shipped model, its card and the DBC file in
# share/robogan, the systemd unit, and the field runtime as a CMake package:
#   find_package(robogan) -> robogan::runtime (model loader and sampler), robogan::can (CAN
#   inventory), robogan::shared (designs, limits, terrains; linked by both).
# Components: runtime (robogan, robogan-kit, data, unit, headers, libraries, package files) and
# trainer (robogan-train), one Debian package each (cmake/RoboganPackaging.cmake).
include(CMakePackageConfigHelpers)

install(TARGETS robogan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(TARGET robogan-kit)
  install(TARGETS robogan-kit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()
if(TARGET robogan-train)
  install(TARGETS robogan-train RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT trainer)
  install(FILES ${PROJECT_SOURCE_DIR}/models/controller.rgc DESTINATION ${CMAKE_INSTALL_DATADIR}/robogan COMPONENT trainer)
endif()

install(FILES ${ROBOGAN_MODEL} DESTINATION ${CMAKE_INSTALL_DATADIR}/robogan RENAME default.rgm COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/models/default.md ${PROJECT_SOURCE_DIR}/runtime/can/robogan.dbc
        ${PROJECT_SOURCE_DIR}/runtime/can/PROTOCOL.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/robogan COMPONENT runtime)

# robogan-inventory@IFACE.service runs `robogan inventory --iface IFACE --watch --report`: its
# ExecStart names robogan under the prefix being installed to (set at install time, so
# --prefix, DESTDIR and cpack all get the right path).
set(unit_in ${PROJECT_SOURCE_DIR}/runtime/systemd/robogan-inventory@.service.in)
set(unit_out ${PROJECT_BINARY_DIR}/systemd/robogan-inventory@.service)
install(CODE "set(ROBOGAN_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
set(ROBOGAN_DATADIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/robogan\")
configure_file(\"${unit_in}\" \"${unit_out}\" @ONLY)" COMPONENT runtime)
install(FILES ${unit_out} DESTINATION lib/systemd/system COMPONENT runtime)

install(TARGETS robogan_runtime robogan_can robogan_shared EXPORT robogan-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
        FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT runtime)
set(robogan_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/robogan)
install(EXPORT robogan-targets NAMESPACE robogan:: DESTINATION ${robogan_cmake_dir} COMPONENT runtime)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/robogan-config.cmake.in
  ${PROJECT_BINARY_DIR}/robogan-config.cmake INSTALL_DESTINATION ${robogan_cmake_dir} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/robogan-config-version.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/robogan-config.cmake ${PROJECT_BINARY_DIR}/robogan-config-version.cmake
        DESTINATION ${robogan_cmake_dir} COMPONENT runtime)
