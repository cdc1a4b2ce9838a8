lf_add_library(text
  SOURCES clip_text.cpp ftfy_badness.cpp ftfy_fix.cpp html_unescape.cpp text_clean.cpp text_tables.cpp
          tokenizer.cpp unicode.cpp word_tokenizer.cpp
  DEPS lf::core lf::io
  PRIVATE_DEPS lf_unicode lf::kernels)
