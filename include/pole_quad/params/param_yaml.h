// The YAML loader of the parameter tables (params/param_table.h): a rosparam file of config/
// read into the tables' structs without a parameter server, for the replay tool
// (evaluation/replay_config.h) and for tests. yaml-cpp stays inside the core (not in this API).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace params {

// Reads every entry present in the YAML document `text` into `object` (keys absent, null, or
// of another shape - a map or list where a value belongs - keep the object's value). False with
// *error: a document that does not parse ("cannot parse SOURCE: ..."), one that is not a map
// ("SOURCE is not a map of names to values"; an empty one is all defaults), or a value that is
// not of the entry's type ("use_imu_yaw = 'maybe' (must be true or false)"). Ranges are not
// checked here (validate()). Never throws.
bool loadYamlEntries(const std::string& text, const std::string& source,
                     const std::vector<Entry>& entries, void* object, std::string* error);

template <class S>
bool loadYaml(const std::string& text, const std::string& source, const Table<S>& table, S* object,
              std::string* error) {
  return loadYamlEntries(text, source, table.entries(), object, error);
}

// The file's text; false with *error "cannot open PATH".
bool readTextFile(const std::string& path, std::string* text, std::string* error);

// Every scalar of the document keyed as the tables name them ("a/b" for nested maps), in
// document order; lists are reported as one key with the value "[...]".
bool flattenYaml(const std::string& text, const std::string& source,
                 std::vector<std::pair<std::string, std::string>>* scalars, std::string* error);

}  // namespace params
}  // namespace pole_quad
