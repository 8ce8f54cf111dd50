# Wrench observer ("Feel and yield", observer part): the wrench_observer node + nodelet
# (lib/libaerial_phri_estimation_nodelets, class aerial_phri::WrenchObserverNodelet), its
# rostests (test/ros/estimation/*.test) and the estimation benchmark. The estimators themselves
# are core (src/core/estimation/, globbed into aerial_phri_core).
add_library(aerial_phri_estimation_nodes src/nodes/observer/wrench_observer.cpp)
target_link_libraries(aerial_phri_estimation_nodes PUBLIC aerial_phri_ros aerial_phri_core ${catkin_LIBRARIES})
add_dependencies(aerial_phri_estimation_nodes ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
set_target_properties(aerial_phri_estimation_nodes PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(wrench_observer_node src/nodes/observer/wrench_observer_node.cpp)
set_target_properties(wrench_observer_node PROPERTIES OUTPUT_NAME wrench_observer)
target_link_libraries(wrench_observer_node aerial_phri_estimation_nodes)

add_library(aerial_phri_estimation_nodelets src/nodes/observer/wrench_observer_nodelet.cpp)
target_link_libraries(aerial_phri_estimation_nodelets aerial_phri_estimation_nodes)

install(TARGETS aerial_phri_estimation_nodes aerial_phri_estimation_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS wrench_observer_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# rostests: flights in lockstep through launch/flight.launch (all nodelets in one manager).
# (cmake/sim.cmake sorts after this file: test for its sources, not its targets.)
if(CATKIN_ENABLE_TESTING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/nodes/simulator/multirotor_sim_nodelet.cpp AND
   EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/control/controller_factory.cpp)
  find_package(rostest REQUIRED)
  file(GLOB ESTIMATION_ROSTESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/estimation/*.test)
  foreach(estimation_rostest ${ESTIMATION_ROSTESTS})
    add_rostest(${estimation_rostest} DEPENDENCIES aerial_phri_estimation_nodelets wrench_observer_node
                aerial_phri_control_nodelets aerial_phri_sim_nodelets)
  endforeach()
endif()

# Benchmark (printed, not a test): one observer update per mode and vehicle.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(estimation_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/bench/estimation_benchmark.cpp)
  target_link_libraries(estimation_benchmark aerial_phri_core benchmark::benchmark)
  target_compile_definitions(estimation_benchmark PRIVATE
    AERIAL_PHRI_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
else()
  message(STATUS "Google Benchmark not found: estimation_benchmark not built")
endif()
