# Install rules and the Debian package (issue 27): bin/dualarm-lab, the shipped data under
# share/dualarm-lab (found at run time relative to the program, core/io/data_dirs.h), the
# desktop entry, icon, AppStream metainfo and man page. `cpack -G DEB` in the build folder
# makes dualarm-lab_<version>_<arch>.deb.

set(_pkg ${CMAKE_CURRENT_SOURCE_DIR}/resources/package)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/package)
configure_file(${_pkg}/dualarm-lab.desktop.in ${_gen}/${DAL_APP_ID}.desktop @ONLY)
configure_file(${_pkg}/dualarm-lab.metainfo.xml.in ${_gen}/${DAL_APP_ID}.metainfo.xml @ONLY)
configure_file(${_pkg}/dualarm-lab.1.in ${_gen}/dualarm-lab.1 @ONLY)

# Man pages are installed gzipped (Debian policy 12.1); -n leaves out the name and time, so
# the package is the same from one build to the next.
find_program(DAL_GZIP gzip REQUIRED)
add_custom_command(OUTPUT ${_gen}/dualarm-lab.1.gz
                   COMMAND ${DAL_GZIP} -9nf -k ${_gen}/dualarm-lab.1
                   DEPENDS ${_gen}/dualarm-lab.1 VERBATIM)
add_custom_target(dal_man ALL DEPENDS ${_gen}/dualarm-lab.1.gz)

install(DIRECTORY scenes/ DESTINATION ${DAL_INSTALL_DATADIR}/scenes FILES_MATCHING PATTERN "*.json")
install(DIRECTORY resources/robots/ DESTINATION ${DAL_INSTALL_DATADIR}/robots)
install(DIRECTORY resources/lessons/ DESTINATION ${DAL_INSTALL_DATADIR}/lessons)
install(FILES resources/docs/scene_schema.md DESTINATION ${DAL_INSTALL_DATADIR}/docs)
install(FILES ${_gen}/${DAL_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${_gen}/${DAL_APP_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${_pkg}/dualarm-lab.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps
        RENAME ${DAL_APP_ID}.svg)
install(FILES ${_gen}/dualarm-lab.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

set(CPACK_PACKAGE_NAME dualarm-lab)
set(CPACK_PACKAGE_VENDOR DualArmLab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "kinematic control of cooperative dual-arm robots (teaching tool)")
set(CPACK_PACKAGE_DESCRIPTION
    "DualArmLab treats two arms holding one object as one redundant manipulator through the
relative Jacobian, stacks tasks of several priorities by null-space projection, raises a
joint-limit task when redundancy runs out and saturates joint velocities (SNS) when a
fault lowers a bound. Every case study is a scene with a lesson; scenes also run headless.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "DualArmLab maintainers <maintainers@users.noreply.dualarmlab.example>"
    CACHE STRING "Maintainer field of the Debian package")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends from the libraries the program links (dpkg-shlibdeps, package dpkg-dev). Qt's
# platform plugins (xcb, offscreen) ship in libqt6gui6, which that already names; the GL
# drivers are found at run time, so software rendering is recommended explicitly.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
include(CPack)
