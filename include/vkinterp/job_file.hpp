#pragma once
// The job file: a JSON description of a batch (docs/JOB_FORMAT.md).

#include <filesystem>
#include <string>
#include <string_view>

#include "vkinterp/batch.hpp"
#include "vkinterp/surface.hpp"

namespace vkinterp {

struct job_read_options {
  // Refuse a points_npy or tangents_npy that resolves outside the job's folder (`base_dir`), with
  // links followed, as `../x.npy`, `/etc/x.npy` or a link out of it do: for jobs from someone
  // else. Off (the default), a job may name any file the process can read.
  bool confine_inputs = false;
};

// Parses a job, validating each curve as it reads it: the evaluators take the result without
// reading it again. Paths inside it (points_npy, tangents_npy) are relative to `base_dir`.
// Throws input_error naming the curve, point and field of the first problem, with line and
// column for malformed JSON.
validated_batch parse_job(std::string_view json_text, const std::filesystem::path& base_dir,
                          const job_read_options& options = {});

// Reads and parses the job file at `path`, its folder the base of the paths inside it; the
// message is prefixed with the file name.
validated_batch load_job(const std::filesystem::path& path, const job_read_options& options = {});

// The surfaces of a job ("surfaces": [...], beside or instead of "curves"; docs/JOB_FORMAT.md),
// each validated as it is read. Throws input_error naming the surface, the row, column and
// field of the first problem.
std::vector<surface> parse_surfaces(std::string_view json_text, const std::filesystem::path& base_dir,
                                    const job_read_options& options = {});
std::vector<surface> load_surfaces(const std::filesystem::path& path, const job_read_options& options = {});

// The job file of `b` (points inline; floats in their shortest exact decimal form), which
// parse_job reads back to the same batch.
std::string job_to_json(const batch& b);

// Parses a JSON array of points ("[[x, y], ...]", or a flat array for 1 component) with
// `components` floats each; `what` names it in messages.
std::vector<float> parse_points(std::string_view json_text, std::uint32_t components, const char* what);

}  // namespace vkinterp
