# Writes OUT, a C++ file holding every built-in shape file of FILES as a string, so that the
# gripsim executable needs no data directory at run time.
set(body "#include <map>\n#include <string>\nnamespace gripsim::io::detail {\nconst std::map<std::string, std::string>& builtinShapeTexts() {\n  static const std::map<std::string, std::string> texts = {\n")
string(REPLACE "|" ";" FILES "${FILES}")
foreach(f ${FILES})
  get_filename_component(name ${f} NAME_WE)
  file(READ ${f} text)
  string(APPEND body "    {\"${name}\", R\"gripsim(${text})gripsim\"},\n")
endforeach()
string(APPEND body "  };\n  return texts;\n}\n}  // namespace gripsim::io::detail\n")
file(WRITE ${OUT}.tmp "${body}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
