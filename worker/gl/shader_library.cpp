#include "gl/shader_library.h"

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "common/error.h"

namespace pf::shaders {
struct EmbeddedFile {
    std::string_view path;
    std::string_view text;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;
}  // namespace pf::shaders

namespace pf::gl {
namespace {

struct Assembler {
    AssembledSource out;
    std::set<std::string> included;

    void addFile(const std::string& path, int depth) {
        if (depth > 16) throw GlError("assemble " + path, "#include nested more than 16 deep");
        if (!included.insert(path).second) return;
        const int number = static_cast<int>(out.files.size());
        out.files.push_back(path);
        out.text += "#line 1 " + std::to_string(number) + "\n";
        std::istringstream in(shaderSource(path));
        std::string line;
        int lineNo = 0;
        static const std::regex includeLine(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
        while (std::getline(in, line)) {
            ++lineNo;
            std::smatch m;
            if (std::regex_match(line, m, includeLine)) {
                addFile(m[1].str(), depth + 1);
                out.text += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(number) + "\n";
            } else {
                out.text += line;
                out.text += '\n';
            }
        }
    }
};

}  // namespace

std::string shaderSource(std::string_view path) {
    if (const char* dir = std::getenv("PHOTONFARM_SHADER_DIR")) {
        std::ifstream f(std::string(dir) + "/" + std::string(path), std::ios::binary);
        if (!f) throw GlError("shaderSource", "no shader '" + std::string(path) + "' in " + dir);
        std::ostringstream s;
        s << f.rdbuf();
        return s.str();
    }
    for (std::size_t i = 0; i < shaders::kEmbeddedFileCount; ++i)
        if (shaders::kEmbeddedFiles[i].path == path) return std::string(shaders::kEmbeddedFiles[i].text);
    throw GlError("shaderSource", "no embedded shader 'shaders/" + std::string(path) + "'");
}

std::vector<std::string> embeddedShaderPaths() {
    std::vector<std::string> paths;
    for (std::size_t i = 0; i < shaders::kEmbeddedFileCount; ++i)
        paths.emplace_back(shaders::kEmbeddedFiles[i].path);
    return paths;
}

AssembledSource assembleShader(std::string_view mainPath, const Defines& defines) {
    Assembler a;
    a.out.text = "#version 450 core\n";
    a.out.files.push_back("<defines>");
    a.out.text += "#line 1 0\n";
    for (const auto& [name, value] : defines) a.out.text += "#define " + name + " " + value + "\n";
    a.addFile(std::string(mainPath), 0);
    return a.out;
}

std::string AssembledSource::rewriteLog(const std::string& log) const {
    // Mesa: "3:41(7): error", NVIDIA: "3(41) : error".
    static const std::regex location(R"(^(\s*)(\d+)(?::(\d+)|\((\d+)\)))");
    std::istringstream in(log);
    std::ostringstream out;
    std::string line;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, location)) {
            const size_t file = std::stoul(m[2].str());
            if (file < files.size()) {
                std::string path = file == 0 ? files[0] : "shaders/" + files[file];
                const std::string lineNo = m[3].matched ? m[3].str() : m[4].str();
                line = m[1].str() + path + ":" + lineNo + line.substr(m.length(0));
            }
        }
        out << line << '\n';
    }
    return out.str();
}

}  // namespace pf::gl
