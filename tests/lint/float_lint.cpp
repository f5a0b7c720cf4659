#include "tests/lint/float_lint.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <sstream>

namespace swarm::test::lint {

namespace {

constexpr std::array kBannedIdentifiers = {
    "float",       "double",     "__float128", "__float80",  "__ibm128",   "_Float16",   "_Float32",
    "_Float64",    "_Float128",  "_Float32x",  "_Float64x",  "float_t",    "double_t",   "float16_t",
    "float32_t",   "float64_t",  "float128_t", "bfloat16_t", "strtod",     "strtof",     "strtold",
    "atof",        "stod",       "stof",       "stold",
};

/// std:: functions that compute in floating point even on integer arguments (std::sqrt(9) is a double).
constexpr std::array kBannedStdFunctions = {
    "sqrt",  "cbrt",  "exp",   "exp2",  "expm1", "log",    "log2",  "log10", "log1p", "pow",   "hypot",
    "sin",   "cos",   "tan",   "asin",  "acos",  "atan",   "atan2", "sinh",  "cosh",  "tanh",  "floor",
    "ceil",  "trunc", "round", "lround", "llround", "fabs", "fmod", "fma",   "erf",   "erfc",  "tgamma",
    "lgamma", "ldexp", "frexp", "modf", "nextafter", "isnan", "isinf", "isfinite",
};

constexpr std::array kBannedHeaders = {
    "cmath", "math.h", "cfloat", "float.h", "tgmath.h", "ctgmath", "numbers", "quadmath.h", "stdfloat",
};

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_hex_digit(char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; }

template <size_t N>
bool contains(const std::array<const char*, N>& list, std::string_view word) {
    return std::any_of(list.begin(), list.end(), [&](const char* w) { return word == w; });
}

class Scanner {
public:
    explicit Scanner(std::string_view text) : s_(text) {}

    std::vector<Finding> run() {
        bool line_start = true;  // only whitespace since the last newline (for preprocessor directives)
        while (i_ < s_.size()) {
            const char c = s_[i_];
            if (c == '\n') {
                ++line_;
                ++i_;
                line_start = true;
                continue;
            }
            if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
                ++i_;
                continue;
            }
            if (c == '/' && peek(1) == '/') {
                skip_line_comment();
                continue;
            }
            if (c == '/' && peek(1) == '*') {
                skip_block_comment();
                continue;
            }
            if (c == '#' && line_start) {
                directive();
                line_start = false;
                continue;
            }
            line_start = false;
            if (c == '"') {
                skip_string();
                continue;
            }
            if (c == '\'') {
                skip_char();
                continue;
            }
            if (is_digit(c) || (c == '.' && is_digit(peek(1)))) {
                number();
                continue;
            }
            if (is_ident_start(c)) {
                identifier();
                continue;
            }
            if (c == ':' && peek(1) == ':') {
                i_ += 2;
                last_was_scope_ = true;
                continue;
            }
            last_ident_.clear();
            last_was_scope_ = false;
            ++i_;
        }
        return std::move(findings_);
    }

private:
    char peek(size_t k) const { return i_ + k < s_.size() ? s_[i_ + k] : '\0'; }
    void report(std::string what) { findings_.push_back({line_, std::move(what)}); }

    void skip_line_comment() {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
    }

    void skip_block_comment() {
        i_ += 2;
        while (i_ < s_.size() && !(s_[i_] == '*' && peek(1) == '/')) {
            if (s_[i_] == '\n') ++line_;
            ++i_;
        }
        i_ = std::min(i_ + 2, s_.size());
    }

    void skip_string() {
        ++i_;
        while (i_ < s_.size() && s_[i_] != '"' && s_[i_] != '\n') {
            if (s_[i_] == '\\') ++i_;
            ++i_;
        }
        if (i_ < s_.size() && s_[i_] == '"') ++i_;
    }

    void skip_char() {
        ++i_;
        while (i_ < s_.size() && s_[i_] != '\'' && s_[i_] != '\n') {
            if (s_[i_] == '\\') ++i_;
            ++i_;
        }
        if (i_ < s_.size() && s_[i_] == '\'') ++i_;
    }

    /// R"delim( ... )delim": everything up to the closing sequence, which may span lines.
    void skip_raw_string() {
        ++i_;  // the opening quote
        std::string delim;
        while (i_ < s_.size() && s_[i_] != '(' && s_[i_] != '\n') delim += s_[i_++];
        const std::string close = ")" + delim + "\"";
        const size_t end = s_.find(close, i_);
        const size_t stop = end == std::string_view::npos ? s_.size() : end + close.size();
        line_ += static_cast<size_t>(std::count(s_.begin() + static_cast<std::ptrdiff_t>(i_),
                                                s_.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
        i_ = stop;
    }

    void identifier() {
        const size_t start = i_;
        while (i_ < s_.size() && is_ident_char(s_[i_])) ++i_;
        const std::string_view word = s_.substr(start, i_ - start);
        // A string-literal prefix: u8"...", L'x', R"(...)", u8R"(...)".
        if (i_ < s_.size() && (s_[i_] == '"' || s_[i_] == '\'')) {
            const bool raw = !word.empty() && word.back() == 'R' &&
                             (word == "R" || word == "u8R" || word == "uR" || word == "UR" || word == "LR");
            if (raw && s_[i_] == '"') {
                skip_raw_string();
                return;
            }
            if (word == "u8" || word == "u" || word == "U" || word == "L") {
                if (s_[i_] == '"') {
                    skip_string();
                } else {
                    skip_char();
                }
                return;
            }
        }
        if (contains(kBannedIdentifiers, word)) report(std::string(word));
        if (last_was_scope_ && last_ident_ == "std" && contains(kBannedStdFunctions, word))
            report("std::" + std::string(word));
        last_ident_ = std::string(word);
        last_was_scope_ = false;
    }

    /// A numeric literal; reports it when it is a floating-point one. Digit separators (1'000) are part of it;
    /// a user-defined suffix (10_sec) is not looked into.
    void number() {
        const size_t start = i_;
        bool floating = false;
        const bool hex = s_[i_] == '0' && (peek(1) == 'x' || peek(1) == 'X');
        const bool bin = s_[i_] == '0' && (peek(1) == 'b' || peek(1) == 'B');
        if (hex || bin) i_ += 2;
        auto digit = [&](char c) { return hex ? is_hex_digit(c) : is_digit(c); };
        auto digits = [&] {
            while (i_ < s_.size() && (digit(s_[i_]) || (s_[i_] == '\'' && digit(peek(1))))) ++i_;
        };
        digits();
        if (!bin && i_ < s_.size() && s_[i_] == '.') {
            floating = true;
            ++i_;
            digits();
        }
        const char e = i_ < s_.size() ? s_[i_] : '\0';
        const bool exponent = hex ? (e == 'p' || e == 'P') : (!bin && (e == 'e' || e == 'E'));
        if (exponent) {
            const char after = peek(1);
            const bool sign = after == '+' || after == '-';
            if (is_digit(sign ? peek(2) : after)) {
                floating = true;
                i_ += sign ? 2 : 1;
                while (i_ < s_.size() && is_digit(s_[i_])) ++i_;
            }
        }
        while (i_ < s_.size() && is_ident_char(s_[i_])) ++i_;  // suffix: u, ll, f, _km ...
        if (floating) report("literal " + std::string(s_.substr(start, i_ - start)));
        last_ident_.clear();
        last_was_scope_ = false;
    }

    /// A preprocessor line: #include <header> is checked; the rest of the line is scanned as code except
    /// for the header name.
    void directive() {
        ++i_;
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
        const size_t start = i_;
        while (i_ < s_.size() && is_ident_char(s_[i_])) ++i_;
        if (s_.substr(start, i_ - start) != "include") return;
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
        if (i_ >= s_.size() || (s_[i_] != '<' && s_[i_] != '"')) return;
        const char close = s_[i_] == '<' ? '>' : '"';
        const size_t name_start = ++i_;
        while (i_ < s_.size() && s_[i_] != close && s_[i_] != '\n') ++i_;
        const std::string_view name = s_.substr(name_start, i_ - name_start);
        if (i_ < s_.size() && s_[i_] == close) ++i_;
        if (contains(kBannedHeaders, name)) report("#include <" + std::string(name) + ">");
    }

    std::string_view s_;
    size_t i_ = 0;
    size_t line_ = 1;
    std::string last_ident_;
    bool last_was_scope_ = false;
    std::vector<Finding> findings_;
};

bool has_source_extension(const std::filesystem::path& p) {
    static const std::array<std::string_view, 9> kExt = {".hpp", ".cpp", ".h", ".cc", ".cxx", ".hh", ".ipp", ".inl", ".tpp"};
    const std::string ext = p.extension().string();
    return std::find(kExt.begin(), kExt.end(), ext) != kExt.end();
}

}  // namespace

std::vector<Finding> find_floating_point(std::string_view text) { return Scanner(text).run(); }

bool is_test_only(const std::filesystem::path& relative) {
    for (const auto& part : relative.parent_path()) {
        const std::string s = part.string();
        if (s == "test" || s == "tests" || s == "testing") return true;
    }
    const std::string stem = relative.stem().string();
    auto ends_with = [&](std::string_view suffix) {
        return stem.size() >= suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    return ends_with("_test") || ends_with("_tests") || stem.rfind("test_", 0) == 0;
}

std::vector<FileFinding> scan_tree(const std::filesystem::path& root, const std::vector<std::string>& dirs,
                                   std::vector<std::string>* scanned) {
    std::vector<FileFinding> out;
    std::vector<std::filesystem::path> files;
    for (const auto& dir : dirs) {
        const auto base = root / dir;
        if (!std::filesystem::is_directory(base)) continue;
        for (const auto& entry : std::filesystem::recursive_directory_iterator(base)) {
            if (!entry.is_regular_file() || !has_source_extension(entry.path())) continue;
            const auto rel = std::filesystem::relative(entry.path(), root);
            if (is_test_only(rel)) continue;
            files.push_back(rel);
        }
    }
    std::sort(files.begin(), files.end());
    for (const auto& rel : files) {
        std::ifstream in(root / rel, std::ios::binary);
        std::stringstream buf;
        buf << in.rdbuf();
        if (scanned) scanned->push_back(rel.generic_string());
        for (auto& f : find_floating_point(buf.str())) out.push_back({rel.generic_string(), std::move(f)});
    }
    return out;
}

}  // namespace swarm::test::lint
