// Loads a module, calls one of its functions and unloads it, from a shared library of its own:
// its dlclose() is bound at run time through the global scope, as the Vulkan loader's is, so it
// reaches the executable's kept-modules dlclose() only where the executable exports one.
#include <dlfcn.h>

#include <cstdio>

extern "C" __attribute__((visibility("default"))) int vkinterp_test_load_call_unload(const char* path,
                                                                                     const char* function) {
  void* module = ::dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!module) {
    std::fprintf(stderr, "module_loader: cannot load %s: %s\n", path, ::dlerror());
    return 1;
  }
  auto f = reinterpret_cast<void (*)()>(::dlsym(module, function));
  if (!f) {
    std::fprintf(stderr, "module_loader: %s has no %s\n", path, function);
    ::dlclose(module);
    return 1;
  }
  f();
  ::dlclose(module);
  return 0;
}
