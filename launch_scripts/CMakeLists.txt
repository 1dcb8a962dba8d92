cmake_minimum_required(VERSION 3.16)
project(ncs_launch)
find_package(catkin REQUIRED)
catkin_package()
# The install space runs on its own (docs/testing.md "Install space"): launch files, the Cyclone DDS
# configuration they point CYCLONEDDS_URI at, and the scripts (rosrun ncs_launch ncs_plots.py).
# The ncs script, its lib/ and its helper scripts are not installed: they install packages and
# build this source checkout.
#catkin_lint: ignore uninstalled_script
catkin_install_python(PROGRAMS scripts/ncs_plots.py scripts/ncs_watch.py scripts/replay_controller.py
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY cyclonedds launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
