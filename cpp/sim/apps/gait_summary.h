// The JSON summary of a cpgwalk-gait run.
#pragma once

#include <string>

#include "gait_options.h"
#include "gait_run.h"

namespace cpgwalk::apps {

class JsonWriter;

/// `"step_adjustment": {"gain", "max_m", "deadband_m"}` (`cpgwalk play`'s key), only when
/// it is on: a run without it writes the summary it always did.
void write_step_adjustment(JsonWriter& j, const engine::StepAdjustment& sa);

/// The summary document: results first (fell, velocities, steps...), then the settings
/// that produced them, so that a summary alone says how to rerun it.
std::string gait_summary_json(const GaitSummary& summary, const GaitOptions& options,
                              const std::string& model_path);

}  // namespace cpgwalk::apps
