// lf/experiment/config_json.h — a config's field list rendered as JSON (for report.json), using
// the same single list of fields that drives YAML and --help.
#pragma once

#include "lf/core/config.h"
#include "lf/io/json.h"

namespace lf::experiment {

/// Every field of cfg (nested groups as objects), in declaration order.
io::Json config_to_json(Config& cfg);

}  // namespace lf::experiment
