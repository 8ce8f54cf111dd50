# The ThreadSanitizer build's own nodelet manager (src/tools/sanitize/, docs/testing.md): Debian's
# executable exports an uninstrumented copy of boost's reference counting that roscpp's calls
# reach, which hides the ordering of every message free from TSan. The wrapper in lib/nodelet/
# (cmake/sanitize_nodelet.sh.in) runs this one for `nodelet manager`. ENABLE_EXPORTS (-rdynamic)
# puts its instrumented copies in the dynamic symbol table, ahead of every library's.
if(AERIAL_PHRI_SANITIZE STREQUAL "thread")
  add_executable(instrumented_nodelet_manager src/tools/sanitize/instrumented_nodelet_manager.cpp)
  target_link_libraries(instrumented_nodelet_manager ${catkin_LIBRARIES})
  set_target_properties(instrumented_nodelet_manager PROPERTIES ENABLE_EXPORTS ON)
  install(TARGETS instrumented_nodelet_manager RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
