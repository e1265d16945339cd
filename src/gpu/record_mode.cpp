// prepare_record(): a job packed for the caller's buffers, recorded into the caller's command
// buffer (docs/EMBEDDING.md, "Record mode").
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

void vulkan_evaluator::record_job(VkCommandBuffer cmd, const detail::job_plan& plan, const buffer_region& in,
                                  const buffer_region& out, detail::unique_descriptor_pool& pool_owner,
                                  std::vector<detail::unique_buffer_view>& view_owners) {
  detail::unique_descriptor_pool pool_made;
  std::vector<detail::unique_buffer_view> views_made;
  std::vector<VkDescriptorSet> sets_made;
  const auto sets = static_cast<std::uint32_t>(plan.chunks.size());
  const VkDescriptorPoolSize pool_sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, first_output * sets},
                                             {output_descriptor_type(), (binding_count - first_output) * sets}};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = sets;
  pool_info.poolSizeCount = 2;
  pool_info.pPoolSizes = pool_sizes;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vk_.vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
  pool_made = {vk_, device_, pool};
  views_made.reserve(plan.chunks.size() * binding_count);
  for (const detail::job_plan::chunk_layout& l : plan.chunks) {
    VkDescriptorSetAllocateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    set_info.descriptorPool = pool;
    set_info.descriptorSetCount = 1;
    const VkDescriptorSetLayout set_layout = set_layout_.get();
    set_info.pSetLayouts = &set_layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    check(vk_.vkAllocateDescriptorSets(device_, &set_info, &set), "vkAllocateDescriptorSets");
    std::array<binding_descriptor, binding_count> descriptors{};
    std::array<VkWriteDescriptorSet, binding_count> writes{};
    for (std::uint32_t k = 0; k < binding_count; ++k) {
      const buffer_region& region = k < first_output ? in : out;
      const VkDeviceSize offset = region.offset + l.at[k], bytes = l.elements[k] * element_size(k);
      if (uses_view(k)) {
        views_made.push_back(detail::make_view(st_, region.buffer, format_of(k), offset, bytes));
        descriptors[k].view = views_made.back().get();
      } else {
        descriptors[k].range = {region.buffer, offset, bytes};
      }
      writes[k] = descriptor_write(set, k, descriptors[k]);
    }
    vk_.vkUpdateDescriptorSets(device_, binding_count, writes.data(), 0, nullptr);
    sets_made.push_back(set);
    pipelines_for(l.r, l.ranges, plan.derivatives);  // compiled now, not while recording
  }
  for (std::size_t i = 0; i < plan.chunks.size(); ++i) {
    const detail::job_plan::chunk_layout& l = plan.chunks[i];
    vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &sets_made[i], 0,
                                nullptr);
    record_dispatches(cmd, l.r, l.ranges, plan.derivatives, l.blocks, {});
  }
  pool_owner = std::move(pool_made);
  view_owners = std::move(views_made);
}

recorded_job vulkan_evaluator::prepare_record_valid(const batch& b, const eval_options& options) {
  const detail::prepared_inputs prepared = checked_prepare(b, options);
  auto s = std::make_unique<recorded_job::state>();
  s->plan = plan_job(b, options);
  s->inputs.assign(s->plan.input_bytes, 0);
  pack_job(b, prepared, s->plan, s->inputs.data());
  s->alignment = job_alignment();
  s->output_usage = output_usage();
  s->ctx = ctx_;
  s->record = [this, alive = std::weak_ptr<char>(alive_)](recorded_job::state& st, VkCommandBuffer cmd,
                                                          buffer_region in, buffer_region out) {
    if (alive.expired()) throw input_error("recorded_job::record: the engine that prepared the job is destroyed");
    std::lock_guard relock(mutex_);
    detail::watch_device(st_, [&] { record_job(cmd, st.plan, in, out, st.descriptor_pool, st.views); });
  };
  return recorded_job(std::move(s));
}

}  // namespace vkinterp::gpu
