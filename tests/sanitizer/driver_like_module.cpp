// A module built without the sanitizers, as a Vulkan driver is, loaded and unloaded by leak_probe
// through module_loader. vkinterp_test_hold_block keeps a heap block in a global for the life of
// the process and never frees it, as lavapipe keeps its L3 cache masks (128 bytes a cache);
// vkinterp_test_lose_block allocates a block and drops the only pointer to it, a real leak.
#include <cstdlib>

extern "C" {
void* vkinterp_test_held_block = nullptr;
void* volatile vkinterp_test_lost_block = nullptr;

void vkinterp_test_hold_block() {
  vkinterp_test_held_block = std::realloc(vkinterp_test_held_block, 128);
}

void vkinterp_test_lose_block() {
  vkinterp_test_lost_block = std::malloc(64);
  vkinterp_test_lost_block = nullptr;
}
}
