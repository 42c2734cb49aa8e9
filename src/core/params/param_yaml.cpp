#include "pole_quad/params/param_yaml.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace pole_quad {
namespace params {

namespace {

// The node at "a/b" without modifying the document (const operator[] on a copy rebound with
// reset(): assigning a yaml-cpp Node would overwrite the node it refers to). A missing key or
// a parent that is not a map: an undefined node.
YAML::Node lookup(const YAML::Node& root, const std::string& path) {
  YAML::Node n;
  n.reset(root);
  std::size_t start = 0;
  for (;;) {
    if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const std::size_t slash = path.find('/', start);
    const YAML::Node& map = n;
    const std::string key =
        path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    YAML::Node child = map[key];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    if (slash == std::string::npos) return child;
    n.reset(child);
    start = slash + 1;
  }
}

bool parse(const std::string& text, const std::string& source, YAML::Node* root,
           std::string* error) {
  try {
    *root = YAML::Load(text);
  } catch (const std::exception& e) {
    *error = "cannot parse " + source + ": " + e.what();
    return false;
  }
  if (!root->IsDefined() || root->IsNull()) return true;  // an empty file: all defaults
  if (!root->IsMap()) {
    *error = source + " is not a map of names to values";
    return false;
  }
  return true;
}

void flatten(const YAML::Node& n, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>* out) {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = prefix + it->first.as<std::string>();
    const YAML::Node v = it->second;
    if (v.IsMap()) {
      flatten(v, key + "/", out);
    } else if (v.IsSequence()) {
      out->emplace_back(key, "[...]");
    } else if (v.IsScalar()) {
      out->emplace_back(key, v.Scalar());
    } else {
      out->emplace_back(key, "");
    }
  }
}

}  // namespace

bool loadYamlEntries(const std::string& text, const std::string& source,
                     const std::vector<Entry>& entries, void* object, std::string* error) {
  try {
    YAML::Node root;
    if (!parse(text, source, &root, error)) return false;
    if (!root.IsMap()) return true;
    for (const Entry& e : entries) {
      const YAML::Node n = lookup(root, e.name);
      if (!n.IsDefined() || n.IsNull() || !n.IsScalar()) continue;
      Value v;
      if (!parseText(e, n.Scalar(), &v, error) || !assign(e, object, v, error)) return false;
    }
    return true;
  } catch (const std::exception& e) {
    // yaml-cpp's iterators and conversions throw on shapes the checks above did not foresee.
    *error = "cannot read " + source + ": " + e.what();
    return false;
  }
}

bool readTextFile(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open " + path;
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

bool flattenYaml(const std::string& text, const std::string& source,
                 std::vector<std::pair<std::string, std::string>>* scalars, std::string* error) {
  try {
    YAML::Node root;
    if (!parse(text, source, &root, error)) return false;
    if (root.IsMap()) flatten(root, "", scalars);
    return true;
  } catch (const std::exception& e) {
    *error = "cannot read " + source + ": " + e.what();
    return false;
  }
}

}  // namespace params
}  // namespace pole_quad
