#include "base/yaml_document.hpp"

#include <yaml-cpp/eventhandler.h>

#include <sstream>

namespace scara {

namespace {

//! Remembers where the document it is handed starts, and ignores the rest.
class DocumentStart : public YAML::EventHandler {
 public:
  int line = 0;
  void OnDocumentStart(const YAML::Mark& mark) override { line = mark.line + 1; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YamlDocument load_yaml_document(const std::string& text) {
  YamlDocument document;
  document.root = YAML::Load(text);
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStart first, second;
  if (parser.HandleNextDocument(first) && parser.HandleNextDocument(second)) document.second_line = std::max(1, second.line);
  return document;
}

}  // namespace scara
