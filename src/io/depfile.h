// SPDX-License-Identifier: MIT
// Depfiles: the dependency files that Make includes and Ninja reads (`depfile =`,
// `deps = gcc`) to learn which files a command read. One syntax serves both, that of the
// depfiles GCC writes (-MD -MP), here with every prerequisite on a line of its own after a
// backslash-newline:
//
//   out.json out.bin: in\ 1.exr config.ocio
//   in\ 1.exr:
//   config.ocio:
//
// The targets come first, in the order given (Ninja requires the first to be the build
// statement's first output); every prerequisite follows once, then gets an empty rule of its
// own so that Make does not stop when an input is deleted or renamed (Ninja skips those
// rules). A prerequisite equal to a target is left out (a file cannot depend on itself).
//
// Escaping, where GNU Make 4.3 and Ninja 1.11 (src/depfile_parser.in.cc) read the result
// the same way:
//   space      -> "\ ", with the n backslashes before it doubled (2n+1 backslashes, then
//                 the space, mean n backslashes and a space to both);
//   '#'        -> "\#"   (Make: a comment otherwise);
//   ':'        -> "\:"   (Make: the rule separator otherwise; Ninja de-escapes it);
//   '$'        -> "$$"   (both: a variable reference otherwise);
//   any other backslash, and the characters a-z A-Z 0-9 + , / _ . ~ ( ) { } @ ! ] -
//   and bytes 0x80-0xFF (UTF-8), are written as they are.
//
// Refused, with Error(invalid_argument) naming the path and the reason, because one of the
// two tools cannot read them back:
//   - an empty path; control characters (newline, carriage return, tab, 0x01-0x1F, 0x7F):
//     they end a line or a name and neither tool has an escape for them;
//   - " & ' * ; < > ? ` | ^ : Ninja ends a file name at them and has no escape (a backslash
//     before them is kept as part of the name);
//   - '=' (Make reads "target: a=b" as a target-specific variable), '%' (a Make pattern),
//     '[' (a Make wildcard: it can match other files), a leading '~' (Make's home
//     directory expansion), a name that holds '(' and ends with ')' (a Make archive member);
//   - a trailing ':' (Ninja reads "name\:" followed by a space as the end of the targets);
//   - a backslash right before '#', ':' or '$', or at the end of the path (Make halves such
//     backslashes, Ninja keeps them: the two tools would read different names).
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace shbake::io {

/// `path` escaped for a depfile (rules above). Throws Error(invalid_argument) if it cannot
/// be represented.
std::string escape_depfile_path(std::string_view path);

/// The depfile text for `targets` (at least one) built from `prerequisites`. Duplicate
/// prerequisites are written once, in first-seen order. Throws Error(invalid_argument) for
/// no targets or for a path that cannot be represented.
std::string format_depfile(std::span<const std::string> targets,
                           std::span<const std::string> prerequisites);

}  // namespace shbake::io
