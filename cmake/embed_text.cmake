# Writes OUT, a C++ source defining `const char* const NAME` with the bytes of IN, so a
# program carries its page without a path to an installed copy. Run by add_custom_command:
#   cmake -DIN=file -DOUT=file.cpp -DNAME=identifier -DNAMESPACE=ns -P embed_text.cmake
file(READ "${IN}" text)
string(FIND "${text}" ")obsctl_embed\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw string's closing delimiter")
endif()
file(WRITE "${OUT}.tmp" "// generated from ${IN} by cmake/embed_text.cmake, do not edit\n"
  "namespace ${NAMESPACE} {\nextern const char* const ${NAME};\n"
  "const char* const ${NAME} = R\"obsctl_embed(${text})obsctl_embed\";\n}\n")
file(RENAME "${OUT}.tmp" "${OUT}")
