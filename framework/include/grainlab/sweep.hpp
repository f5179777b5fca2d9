#pragma once
// Sweeps: a document's optional "sweep" block expands into variant documents, one per
// combination of its axes (docs/sweeps.md). The expansion is pure (no files, no runs); the
// grainlab executable writes and runs the variants.
#include <string>
#include <utility>
#include <vector>

#include "grainlab/params.hpp"

namespace grainlab {

class Registry;

struct SweepAxis {
  std::string name;
  std::string pointer;    // either a JSON pointer into the document ...
  std::string component;  // ... or a component id (with param: one of its params)
  std::string param;
  std::vector<json> values;
  std::vector<std::string> labels;  // given or defaulted, unique, one per value
};

struct SweepVariant {
  std::size_t index = 0;
  std::string label;   // "fluid=piso_compressible,drag=ergun"
  std::string folder;  // "001_fluid=piso_compressible-drag=ergun"
  std::vector<std::pair<std::string, std::string>> changes;  // axis name -> value label
  std::vector<std::size_t> value_index;                      // per axis
  json doc;               // base minus "sweep", changes applied, experiment renamed
  std::string doc_hash;   // of doc as written (sweep_doc_hash)
};

struct Sweep {
  std::string name;
  std::string combine = "grid";
  std::vector<SweepAxis> axes;
  std::string reference_label;  // empty: no reference
  // The first N stages, run once from the base document (stages cut to N, no sweep); every
  // variant resumes from their last checkpoint, so a variant's changes act from stage N on.
  std::size_t shared_stages = 0;
  json shared_doc;            // that document (null when shared_stages is 0)
  std::string shared_hash;
  json options = json::object();  // jobs, threads, slurm as given
  std::vector<SweepVariant> variants;
};

// Expands doc["sweep"]; InputError messages are "<json pointer>: message" (no file name).
// The variants are not validated against the registry here.
Sweep expand_sweep(const json& doc);

// load + overrides + validate the base (with its sweep block) + expand + validate every
// variant. Messages: "FILE: /sweep/axes/1/values/0: ..." where a problem comes from an axis
// value, else "FILE [variant LABEL]: /pointer: ...".
Sweep resolve_sweep(const std::string& path, const std::vector<std::string>& overrides,
                    const Registry& reg);

// 16 hex digits (FNV-1a 64) of the document's compact JSON text.
std::string sweep_doc_hash(const json& doc);
// Only [A-Za-z0-9._=-] kept, others become '-'.
std::string sanitize_label(const std::string& label);

}  // namespace grainlab
