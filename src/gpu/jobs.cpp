// Tickets and recorded jobs: the public handles on a job of gpu/jobs.hpp.
#include "gpu/jobs.hpp"

#include <chrono>
#include <cstdint>
#include <utility>

#include "core/chunking.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

recorded_job::recorded_job(std::unique_ptr<state> s) noexcept : state_(std::move(s)) {}
recorded_job::~recorded_job() = default;
recorded_job::recorded_job(recorded_job&&) noexcept = default;
recorded_job& recorded_job::operator=(recorded_job&&) noexcept = default;

VkDeviceSize recorded_job::input_bytes() const noexcept {
  return state_->plan.input_bytes;
}
VkDeviceSize recorded_job::output_bytes() const noexcept {
  return state_->plan.output_bytes;
}
VkDeviceSize recorded_job::alignment() const noexcept {
  return state_->alignment;
}
VkBufferUsageFlags recorded_job::input_usage() const noexcept {
  return VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
}
VkBufferUsageFlags recorded_job::output_usage() const noexcept {
  return state_->output_usage;
}
const void* recorded_job::inputs() const noexcept {
  return state_->inputs.data();
}

void recorded_job::record(VkCommandBuffer commands, const buffer_region& inputs, const buffer_region& outputs) {
  if (!commands) throw input_error("recorded_job::record: the command buffer is null");
  const char* caller = "recorded_job::record";
  detail::check_region(caller, inputs, "input", input_bytes(), state_->alignment, "the job");
  detail::check_region(caller, outputs, "output", output_bytes(), state_->alignment, "the job");
  if (!state_->views.empty()) throw input_error("recorded_job::record: the job is recorded already");
  state_->record(*state_, commands, inputs, outputs);
}

samples recorded_job::unpack(const void* outputs) const {
  if (!outputs) throw input_error("recorded_job::unpack: the output bytes are null");
  return state_->plan.unpack(static_cast<const unsigned char*>(outputs));
}

ticket::ticket(std::shared_ptr<detail::gpu_job> job) noexcept : job_(std::move(job)) {}
ticket::~ticket() = default;
ticket::ticket(ticket&&) noexcept = default;
ticket& ticket::operator=(ticket&&) noexcept = default;

wait_status ticket::wait(std::chrono::nanoseconds timeout) {
  if (!job_) throw input_error("ticket::wait: the ticket is empty");
  const auto ns = timeout.count() <= 0 ? 0 : static_cast<std::uint64_t>(timeout.count());
  return job_->wait(ns) ? wait_status::ready : wait_status::timeout;
}

samples ticket::get() {
  if (!job_) throw input_error("ticket::get: the ticket is empty");
  std::shared_ptr<detail::gpu_job> job = std::move(job_);
  return job->collect();
}

}  // namespace vkinterp
