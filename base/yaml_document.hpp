#pragma once
// The one YAML document of a file, for every strict reader (robot, calibration, camera).
#include <yaml-cpp/yaml.h>

#include <string>

namespace scara {

struct YamlDocument {
  YAML::Node root;           //!< the first document (null when the text has none)
  int second_line = 0;       //!< 1-based line where a second document starts; 0 when there is none
};

//! Parses the first document and notes whether another follows. yaml-cpp's LoadAll is not used:
//! on a stray ',' it produces empty documents until memory runs out. Throws YAML::Exception.
YamlDocument load_yaml_document(const std::string& text);

}  // namespace scara
