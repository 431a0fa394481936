# CPack: `cpack -G DEB` in the build folder makes robocal_<version>_<arch>.deb
# (docs/install.md). The package holds what `cmake --install` installs below
# /usr: bin/robocal, lib/robocal/plugins/*.so, share/robocal/, the headers,
# the static libcal modules and lib/cmake/robocal (find_package(robocal)).
# Depends: the Debian runtime libraries robocal and its plugins link, found
# by dpkg-shlibdeps (package dpkg-dev); Suggests: the -dev packages a plugin
# author needs for find_package(robocal).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME robocal)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "robocal developers")
set(CPACK_PACKAGE_CONTACT "robocal developers <robocal@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "calibration of vision-guided industrial robots (kinematics, hand-eye, camera)")
set(CPACK_PACKAGE_DESCRIPTION
    "robocal estimates the kinematic parameters of a robot, the hand-eye pose, the pose of the "
    "calibration object and the camera in one Gauss-Markov adjustment, with standard deviations "
    "and significance tests. Includes the robocal command, its sensor and target plugins, robot "
    "models, targets and scenarios, and the CMake package for out-of-tree plugins.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # robocal_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Debian's VTK renders through X only, even offscreen: without a display
# `robocal report` starts its own Xvfb (app/report/offscreen_display.cc).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "xvfb")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "cmake, g++, libeigen3-dev, libceres-dev, libopencv-dev, nlohmann-json3-dev, libyaml-cpp-dev, libtinyxml2-dev")
# Only the packaging: the CPack config is written into the build folder.
include(CPack)
