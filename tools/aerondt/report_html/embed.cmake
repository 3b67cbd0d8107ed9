# cmake -DIN=template.html -DOUT=template_data.cpp -P embed.cmake
# The report.html template as a byte array (a string literal that long would
# trip -Woverlength-strings), so the `aerondt` executable needs no data file.
file(READ "${IN}" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){24})" "\\1\n" bytes "${bytes}")
file(WRITE "${OUT}.tmp"
"// Generated from ${IN} by embed.cmake: do not edit.
#include <cstddef>

namespace aerondt::report_html {
namespace {
const unsigned char kBytes[] = {
${bytes}
};
}  // namespace
extern const char* const kTemplate;
extern const std::size_t kTemplateSize;
const char* const kTemplate = reinterpret_cast<const char*>(kBytes);
const std::size_t kTemplateSize = sizeof(kBytes);
}  // namespace aerondt::report_html
")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
