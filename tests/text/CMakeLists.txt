# The tokenizer's parity tests need the Unicode classes and normalisation of utf8proc; a build
# without it (e.g. the GPU machine's) tokenizes ASCII exactly only, so they are not registered there.
if(LF_HAVE_UTF8PROC)
  lf_add_test(lf_text_tokenizer_tests
    SOURCES tokenizer_golden_test.cpp tokenizer_unit_test.cpp
    DEPS lf::text
    LABELS golden)
else()
  message(STATUS "lf: utf8proc missing: tokenizer parity tests not registered (docs/text.md)")
endif()
lf_add_test(lf_text_word_tokenizer_tests SOURCES word_tokenizer_test.cpp DEPS lf::text LABELS unit)
