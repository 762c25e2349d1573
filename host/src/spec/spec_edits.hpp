// obsctl synth --set KEY=VALUE: a spec derived from a file by changing keys, so that a
// build file states what it wants (firmware.rate_hz = 5000) instead of rewriting TOML
// text. The value is TOML (5000, "float", [[1.0, 0.0]], {gamma = "1.3*gamma"}); the
// result is checked by the spec loader like any file, its errors naming the key.
#pragma once

#include <string>
#include <vector>

namespace obsctl {

struct SpecEdit {
  std::string key;    // dotted: "firmware.rate_hz", "plant.true.A"
  std::string value;  // TOML value text
};

// "KEY=VALUE"; throws InputError (file "--set") when there is no '=' or no key.
SpecEdit parseSpecEdit(const std::string& text);

// The spec file's text (read from path) with the edits applied in order, written out as
// TOML by toml++ (keys in its sorted order, comments dropped) after a banner naming the
// file and the edits. Deterministic. Throws InputError for a malformed file, a value that
// is not TOML, or a key through something that is not a table.
std::string editedSpecText(const std::string& text, const std::string& path, const std::vector<SpecEdit>& edits);

}  // namespace obsctl
