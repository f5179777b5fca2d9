// Fuzz target: any text as an experiment document (XML when it starts with '<', else JSON)
// through what `grainlab validate` does: parse, validate against the schema and the plugins'
// declarations, fill defaults, and write it back in both syntaxes. Bad input must end in
// grainlab's InputError; any other exception, a crash, a leak or UB is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>
#include <grainlab/registry.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The plugins of GRAINLAB_PLUGIN_PATH or the build tree, loaded once.
  static const grainlab::Registry& reg = grainlab::default_registry();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto first = text.find_first_not_of(" \t\r\n");
  const bool xml = first != std::string::npos && text[first] == '<';
  try {
    grainlab::json doc = grainlab::parse_document(text, xml ? "fuzz.xml" : "fuzz.json");
    (void)grainlab::to_json_text(doc);
    (void)grainlab::json_to_xml(doc);
    const auto errors = grainlab::validate_experiment(doc, reg);
    if (errors.empty()) (void)grainlab::to_json_text(doc);  // the resolved document, as --print writes it
  } catch (const grainlab::InputError&) {
    // refused as bad input: expected
  }
  return 0;
}
