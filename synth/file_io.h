// base/file_io.h for the synthesis layer: the same operations, with every base::FileError
// turned into a SynthError(SourceLocation{path}, message) in this one place.
#pragma once

#include <string>
#include <string_view>

namespace gesturelab::synth {

// The whole file (binary-safe). Throws SynthError located at `path`; `what` (e.g. "APML file"),
// when given, starts the message: "APML file: cannot open for reading: No such file or
// directory".
std::string readFile(const std::string& path, std::string_view what = {});

// Replaces `path` atomically with `content` (a failure leaves the old file and its directory as
// they were): what every exporter and writeWav write through. Throws SynthError located at
// `path`.
void writeFileAtomically(const std::string& path, std::string_view content);

}  // namespace gesturelab::synth
