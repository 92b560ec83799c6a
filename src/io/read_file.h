// Reading a whole file, with the one-line errors every loader uses.
#pragma once

#include <string>

namespace fastshade::io {

// The file's bytes; throws Error "PATH: no such file" or "PATH: cannot read: <reason>".
std::string ReadWholeFile(const std::string& path);

}  // namespace fastshade::io
