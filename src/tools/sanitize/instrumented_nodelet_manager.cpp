// The nodelet manager of the ThreadSanitizer build (docs/testing.md): `nodelet manager` as
// Debian's /usr/lib/nodelet/nodelet runs it (ros::init, a nodelet::Loader with its ROS services on
// "~", spin), but compiled with -fsanitize=thread. The build's nodelet wrapper
// (lib/nodelet/nodelet) runs it for the `manager` command only; `load`, `unload` and `standalone`
// stay Debian's.
//
// Why it exists: an executable's exported weak symbols come first in the dynamic linker's lookup.
// Debian's manager exports its own copy of boost's inline reference counting
// (boost::detail::sp_counted_base::release and friends), so roscpp's calls, which are not bound
// inside libroscpp, reach that uninstrumented copy. TSan then never sees the atomic decrement that
// orders our last read of a message before its free on another thread, and reports a race that
// is not one (50 of the 52 reports left in the TSan subset ran through it). Here the executable
// exports instrumented copies instead (ENABLE_EXPORTS, and the table below so they are emitted).
//
// Exit: nodelet_core's Loader destructor frees its nodelet map and then destroys the bonds, whose
// pending "bond broken" callbacks call Loader::unload on the freed map (the use-after-free that
// scripts/sanitize/asan.supp names; under TSan it crashes the runtime). The manager therefore
// unloads every nodelet with Loader::clear() (each nodelet's destructor runs, as in Debian's
// manager) and then ends the process without running the Loader's destructor.
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <boost/smart_ptr/detail/sp_counted_base.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

// Taking their addresses in a table the compiler must keep (`used`) makes it emit these inline
// members out of line (weak), and ENABLE_EXPORTS puts them in the dynamic symbol table, where
// roscpp's calls find them first.
using Counted = boost::detail::sp_counted_base;
[[gnu::used]] void (Counted::*const kExportedRefcount[])() = {
    &Counted::add_ref_copy, &Counted::release, &Counted::weak_add_ref, &Counted::weak_release};
[[gnu::used]] bool (Counted::*const kExportedLock)() = &Counted::add_ref_lock;

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "manager") != 0) {
    std::fprintf(stderr,
                 "instrumented_nodelet_manager: only the 'manager' command is served here "
                 "(got '%s'); the build's nodelet wrapper runs Debian's nodelet for the others\n",
                 argc < 2 ? "" : argv[1]);
    return 2;
  }
  ros::init(argc, argv, "manager");
  auto* loader = new nodelet::Loader();  // NOLINT: not deleted, see the file comment
  ros::spin();
  loader->clear();
  ros::shutdown();
  std::fflush(nullptr);
  std::_Exit(0);
}
