#pragma once
// The evaluation job / result schema as JSON (what an MPI backend ships); an exact round trip.
// Reading throws FileError naming the field for text that is not one.

#include <string>

#include "tpg/eval/job.hpp"

namespace tpg {

std::string eval_job_json(const EvalJob& job);
EvalJob eval_job_from_json(const std::string& text);
std::string eval_result_json(const EvalResult& result);
EvalResult eval_result_from_json(const std::string& text);

}  // namespace tpg
