#include "report/junit.hpp"

namespace hilbench::bench {

std::string xml_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default:
                // XML 1.0 has no escape for control characters: the loaders
                // refuse them in names, and anything else that carries one
                // (a cause quoting a file) gets '?' instead.
                o += (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') || c == 0x7F ? '?' : c;
        }
    }
    return o;
}

std::string junit_xml(const std::string& suite, const std::vector<CheckOutcome>& checks, const std::string& cause,
                      double wall_s) {
    int failures = 0;
    for (const auto& c : checks) failures += c.as_expected ? 0 : 1;
    if (!cause.empty()) ++failures;
    const std::string cls = xml_escape(suite);
    std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    x += "<testsuite name=\"" + cls + "\" tests=\"" + std::to_string(checks.size() + 1) + "\" failures=\"" +
         std::to_string(failures) + "\" time=\"" + std::to_string(wall_s) + "\">\n";
    x += "  <testcase classname=\"" + cls + "\" name=\"run completed\">";
    if (!cause.empty()) x += "<failure message=\"" + xml_escape(cause) + "\"/>";
    x += "</testcase>\n";
    for (const auto& c : checks) {
        x += "  <testcase classname=\"" + cls + "\" name=\"" + xml_escape(c.name) + "\">";
        if (!c.as_expected) {
            x += "<failure message=\"" +
                 xml_escape(c.name + ": value " + std::to_string(c.value) + " " + c.unit + ", limit " +
                            std::to_string(c.limit) + (c.passed ? " (expected to fail)" : "") +
                            (c.detail.empty() ? "" : ", " + c.detail)) +
                 "\"/>";
        }
        x += "</testcase>\n";
    }
    x += "</testsuite>\n";
    return x;
}

}  // namespace hilbench::bench
