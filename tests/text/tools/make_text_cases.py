# Regenerates tests/text/text_cases.json: expected outputs of ftfy 6.3.1, html.unescape and str.lower
# for hand-made inputs. Needs ftfy 6.3.1 importable (pip, or FTFY_SRC=<checkout of tag v6.3.1>).
# Usage: python3 tests/text/tools/make_text_cases.py tests/text/text_cases.json
import json, html, sys
import os
if os.environ.get('FTFY_SRC'):
    sys.path.insert(0, os.environ['FTFY_SRC'])
import ftfy
from ftfy.badness import is_bad

words = ["café", "naïve", "señor", "Straße", "voilà le travail", "“quoted”", "it’s", "€5", "Ελληνικά",
         "Москва", "Żółć", "façade — déjà vu…", "Ünïcödé", "日本語", "😀 emoji", "ß",
         "Crème brûlée", "Łódź", "Ärger über Öl", "“Hello” – ‘world’", "ĳs", "résumé • naïve"]
encs = ["latin-1", "windows-1252", "windows-1251", "windows-1250", "windows-1253", "windows-1254",
        "windows-1257", "iso-8859-2", "macroman", "cp437"]
ftfy_inputs = []
for w in words:
    b = w.encode("utf-8")
    for e in encs:
        try:
            ftfy_inputs.append(b.decode(e))
        except UnicodeDecodeError:
            pass
    ftfy_inputs.append(b.decode("windows-1252", errors="replace"))
ftfy_inputs += [
    "&amp;lt; &EACUTE; &ntilde;&Ntilde;&NTILDE;&nTILDE; &#233; &#x1F600; &#128; &#0; &#xD800; &notanentity;",
    "a < b &amp; c", "line one &amp;\nline <two> &amp;\nthree &amp;",
    "\x1b[36;44mblue\x1b[0m text", "tab\there\x07bell\x0bvt\ufeffbom\u206aarabic\ufffcobj",
    "cr\r\nlf\rcr\u2028ls\u2029ps\x85nel", "ﬀ ﬁ ﬂ ﬃ ﬄ ﬅ ﬆ Ĳ ĳ ǅ ŉ", "ＡＢＣ　ｄｅｆ！？ ｶﾀｶﾅ ﾟ",
    "\u02bcquote\u201b \u201e\u201f", "e\u0301 a\u0308 \u1100\u1161", "\x80\x81\x8d\x9f c1", "caf\xe9 \x96 dash",
    "The cafÃ© and cafÃ© again", "voilÃ  le", "Ã  la", "ÃƒÂ© double", "â€œsmartâ€\x9d", "â€œmissingâ€�",
    "Ã©tÃ©", "I â™¥ NY", "Ð¿Ñ€Ð¸Ð²ÐµÑ‚", "Ã¼ber", "NapÃ³les", "Ã\xa0 bientÃ´t", "",
    "plain ascii text", "¯\\_(ツ)_/¯", "(╯°□°）╯︵ ┻━┻", "Â£100", "10Â°C", "Ã¶", "P&EACUTE;REZ",
    "BUNDESSTRA&SZLIG;E", "&#55357;&#56832;", "&lt;&gt;", "&#x110000; &#99999999999999;",
    "mixed cafÃ© and café", "a\u0345b", "Ὀδυσσεύς", "ΟΔΥΣΣΕΥΣ", "İstanbul", "ǅemal",
]
ftfy_inputs = list(dict.fromkeys(ftfy_inputs))
ftfy_cases = [[s, ftfy.fix_text(s)] for s in ftfy_inputs]
bad_cases = [[s, bool(is_bad(s))] for s in ftfy_inputs]
html_inputs = ["&amp &amp; &AMP; &ampx &notit; &notin; &lt;&gt;&quot;&apos;", "&#65;&#x41;&#X41 &#65",
               "&#128;&#150;&#159;&#129; &#0; &#13; &#1; &#x7f; &#xfdd0; &#xfffe; &#x10ffff; &#x1fffe;",
               "&#xD800; &#1114112; &#99999999999999999999; &#; &#x; &", "&;&x;&#",
               "&hellip;&mdash;&ndash;&lsquo;&rsquo;&ldquo;&rdquo;&eacute;&nbsp;&copy &reg &frac12;",
               "&NotNestedGreaterGreater; &acE; &ThickSpace; &fjlig; &bne;", "&AElig &aeligx &Eacute;s",
               "&" + "a" * 40 + ";", "&amp;amp;", "AT&T &c. R&D", "&caf\xe9; &ampé"]
html_cases = [[s, html.unescape(s)] for s in html_inputs]
lower_inputs = ["HELLO World", "İSTANBUL", "ΟΔΥΣΣΕΥΣ", "ΑΣ ΑΣ.", "Σ", "aΣb", "ΌΣΟΣ'", "ÀÉÎÕÜ ÐÞ",
                "ǅ ǈ ǋ", "ＡＢＣ", "ⅠⅡⅢ", "ẞ", "Ω K Å"]
lower_cases = [[s, s.lower()] for s in lower_inputs]
json.dump({"ftfy": ftfy_cases, "is_bad": bad_cases, "html_unescape": html_cases, "lower": lower_cases},
          open(sys.argv[1], "w"), ensure_ascii=True, indent=0)
print(len(ftfy_cases), sum(1 for a, b in ftfy_cases if a != b), "changed")
