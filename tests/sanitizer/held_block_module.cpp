// A module that keeps a heap block in a global for the life of the process and never frees it,
// as a Vulkan driver does (lavapipe's L3 cache masks: 128 bytes a cache). Loaded and unloaded by
// leak_probe.
#include <cstdlib>

extern "C" {
void* vkinterp_test_held_block = nullptr;

void vkinterp_test_hold_block() {
  vkinterp_test_held_block = std::realloc(vkinterp_test_held_block, 128);
}
}
