// Reading a whole file, with the one-line errors every loader uses.
#pragma once

#include <string>

namespace fastshade::io {

// The file's bytes; throws Error "PATH: no such file", "PATH: is a directory", "PATH: is not a
// regular file" (a FIFO or device, which could block the read) or "PATH: cannot read: <reason>".
std::string ReadWholeFile(const std::string& path);

}  // namespace fastshade::io
