// Scores one participant from what its processes wrote: teach.json (ersa teach) and result.json
// (ersa run), with the PAC-U-style rubric of study/pacu.hpp (the project's own assumption).
#pragma once

#include <string>

#include "batch/participant_row.hpp"
#include "study/pacu.hpp"

namespace ersa::batch {

// Fills hints, undos, teach_time_s and errors from teach.json. A missing teach.json (e.g. a
// replayed session whose `ersa program` writes none) leaves them empty; a malformed one is an error.
Expected<bool> read_teach_json(const std::string& path, ParticipantRow& row);

// Fills objects_total/correct, end_reason, program_quality and pacu_level from result.json, read
// strictly through its declarations (study/run_report.hpp): a malformed file is an error naming the field.
Expected<bool> read_result_json(const std::string& path, const study::Rubric& rubric, ParticipantRow& row);

}  // namespace ersa::batch
