// A dlclose() that keeps every module loaded, linked into each executable of a sanitizer build
// (the CMake option VKINTERP_KEEP_LOADED_MODULES; docs/RELIABILITY.md).
//
// The Vulkan loader unloads the driver and the layers in vkDestroyInstance. A block that a driver
// keeps in a global for the life of the process then has its only pointer in unmapped memory, and
// LeakSanitizer reports it as a direct leak allocated from "<unknown module>", which no
// suppression can name: lavapipe keeps its L3 cache masks (128 bytes a cache, allocated on AMD Zen
// hosts only) so. With the module kept loaded its globals stay roots, the block stays reachable,
// and a leak that is real is reported with its module's name. The program's own memory is not
// affected: a block it loses is as unreachable as before, and reported.
//
// An executable exports the definition (--export-dynamic-symbol=dlclose, set where this file is
// linked), so the loader's calls, and any module's, bind to it instead of libc's.
extern "C" int dlclose(void* /*handle*/) {
  return 0;
}
