# The install, the CMake package and the forager-sim Debian package, used as an outside project
# uses them (issue 19). Both reuse this build's artefacts: no second build of the project.
#
# install_example_test: cmake --install into a temporary prefix; examples/my_controller
#   configured and built against it from a clean folder; its in-loop tests; the installed
#   forager run and batch with the example's controller.
add_test(NAME install_example_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_against_install.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# package_sim_test: cpack makes forager-sim_<version>_<arch>.deb, which is unpacked into a
#   scratch root and used there (scripts/package_sim.sh).
add_test(NAME package_sim_test
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/package_sim.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_example_test package_sim_test PROPERTIES
  LABELS "package;egl" TIMEOUT 1200 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  ENVIRONMENT "EGL_PLATFORM=surfaceless;FORAGER_PACKAGE_NO_BUILD=1")
