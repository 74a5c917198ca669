# Script mode helper of EmbedFile.cmake: writes IN as a raw string literal into OUT.
file(READ ${IN} content)
string(FIND "${content}" ")fabric_embed\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter")
endif()
file(WRITE ${OUT} "// Generated from ${IN}; do not edit.\n#include <string_view>\nnamespace ${NS} {\nstd::string_view ${SYM}() {\n  static constexpr char kText[] = R\"fabric_embed(${content})fabric_embed\";\n  return {kText, sizeof(kText) - 1};\n}\n}  // namespace ${NS}\n")
