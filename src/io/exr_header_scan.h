// SPDX-License-Identifier: MIT
// A check of an OpenEXR file's headers before OpenEXR reads them (internal to src/io).
//
// OpenEXR 3.1 allocates what an attribute's size field declares before it finds that the
// file is shorter: 345 bytes found by fuzzing declare a 1.6 GB attribute, which costs that
// much address space (and, under AddressSanitizer, 200 MB of shadow written and seconds of
// time). This walks the attribute list of every header (file layout: magic, version
// field, then per header name\0 type\0 int32 size, value..., ending in \0; multi-part files
// have several headers ending in an empty one) and refuses a declared size larger than the
// rest of the file, and a name longer than 31 bytes in a file without the long-names flag
// (version bit 10): OpenEXR reads such a name only in part and the rest as what follows,
// so the walk would no longer see the size fields OpenEXR reads (fuzzing found two files
// of under 1 KB that made OpenEXR allocate 1 and 1.9 GB that way; writers set the flag for
// longer names). It refuses nothing else: any other irregularity ends the walk and is
// left to OpenEXR to report.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace shbake::io {

/// Throws Error(invalid_input) "PATH: reading header: ..." naming the attribute if one
/// declares more bytes than remain in the file, and Error(limit) if the data window or a
/// tile has more than max_pixels pixels (--max-pixels, applied before OpenEXR opens the
/// file and sizes its buffers by them); returns otherwise.
void check_exr_attribute_sizes(const std::string& path,
                               std::int64_t max_pixels = std::numeric_limits<std::int64_t>::max());

}  // namespace shbake::io
