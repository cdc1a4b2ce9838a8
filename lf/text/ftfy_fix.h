// lf/text/ftfy_fix.h — a C++ re-implementation of ftfy 6.3.1's fix_text() with default settings
// (the first stage of CLIP's text cleaning): per-line HTML unescaping ("auto": off once a line
// contains '<'), fix_encoding (UTF-8 mis-decoded as latin-1 / sloppy windows-125x / iso-8859-2 /
// macroman / cp437, with restore_byte_a0 and replace_lossy_sequences, guided by ftfy's badness
// heuristic), fix_c1_controls, fix_latin_ligatures, fix_character_width, uncurl_quotes,
// fix_line_breaks, fix_surrogates, remove_terminal_escapes, remove_control_chars and NFC,
// repeated until stable. Not implemented: decode_inconsistent_utf8 (mojibake embedded in text
// that is otherwise not re-decodable as a whole) — such text is left as ftfy's later steps leave it.
#pragma once

#include "lf/text/unicode.h"

namespace lf::text {

/// ftfy.fix_text(text) with ftfy 6.3.1 defaults (see above for the one missing step).
U32 ftfy_fix_text(const U32& text);
/// ftfy.fix_encoding(text): repeated single-byte re-decoding while the badness heuristic fires.
U32 ftfy_fix_encoding(const U32& text);
/// ftfy.badness.is_bad(text): true when the text contains a sequence typical of mojibake.
bool ftfy_is_bad(const U32& text);

}  // namespace lf::text
