// lf/text/html_unescape.h — HTML character references: Python's html.unescape (HTML5 named
// references incl. the legacy ones without ';', longest-prefix rule, numeric references with the
// cp1252 remapping of &#128;-&#159; and the invalid-code-point rules) and ftfy's stricter
// unescape_html (only '&name;' / '&#NN;' forms, plus upper-cased names like &EACUTE;).
#pragma once

#include "lf/text/unicode.h"

namespace lf::text {

/// Python 3 html.unescape(s).
U32 html_unescape(const U32& s);
/// ftfy.fixes.unescape_html(s) (ftfy 6.3.1).
U32 ftfy_unescape_html(const U32& s);

}  // namespace lf::text
