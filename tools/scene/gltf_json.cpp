#include "scene/gltf_json.h"

#include <charconv>
#include <cstdint>
#include <limits>
#include <system_error>
#include <unordered_set>

namespace tessera::scene::gltf {

const JsonValue* JsonValue::find(std::string_view key) const {
    for (const auto& [name, value] : object)
        if (name == key) return &value;
    return nullptr;
}

const char* json_kind_name(JsonValue::Kind kind) {
    switch (kind) {
        case JsonValue::Kind::null:
            return "null";
        case JsonValue::Kind::boolean:
            return "a boolean";
        case JsonValue::Kind::number:
            return "a number";
        case JsonValue::Kind::string:
            return "a string";
        case JsonValue::Kind::array:
            return "an array";
        case JsonValue::Kind::object:
            return "an object";
    }
    return "?";
}

namespace {

void append_utf8(std::string& out, uint32_t code_point) {
    if (code_point < 0x80) {
        out += char(code_point);
    } else if (code_point < 0x800) {
        out += char(0xC0 | (code_point >> 6));
        out += char(0x80 | (code_point & 0x3F));
    } else if (code_point < 0x10000) {
        out += char(0xE0 | (code_point >> 12));
        out += char(0x80 | ((code_point >> 6) & 0x3F));
        out += char(0x80 | (code_point & 0x3F));
    } else {
        out += char(0xF0 | (code_point >> 18));
        out += char(0x80 | ((code_point >> 12) & 0x3F));
        out += char(0x80 | ((code_point >> 6) & 0x3F));
        out += char(0x80 | (code_point & 0x3F));
    }
}

// Recursive descent; the depth limit bounds the recursion, so no input can exhaust the stack.
class Parser {
  public:
    Parser(std::string_view text, int max_depth) : text_(text), max_depth_(max_depth) {}

    Result<JsonValue> parse_document() {
        static constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
        if (text_.substr(0, kByteOrderMark.size()) == kByteOrderMark) pos_ = kByteOrderMark.size();
        JsonValue root;
        if (!parse_value(root, 0)) return error_status();
        skip_whitespace();
        if (pos_ != text_.size()) {
            fail("unexpected characters after the JSON value");
            return error_status();
        }
        return root;
    }

  private:
    bool fail(const std::string& what) {
        if (error_.empty()) {
            error_ = what;
            error_pos_ = pos_;
        }
        return false;
    }

    Status error_status() const {
        size_t line = 1, column = 1;
        for (size_t i = 0; i < error_pos_ && i < text_.size(); ++i) {
            if (text_[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        return {ErrorCode::bad_format, "JSON syntax error at line " + std::to_string(line) +
                                           " column " + std::to_string(column) + ": " + error_};
    }

    bool at_end() const { return pos_ >= text_.size(); }
    char peek() const { return at_end() ? '\0' : text_[pos_]; }

    void skip_whitespace() {
        while (!at_end()) {
            const char c = text_[pos_];
            if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
            ++pos_;
        }
    }

    bool expect_literal(std::string_view literal) {
        if (text_.substr(pos_, literal.size()) != literal) return fail("invalid literal");
        pos_ += literal.size();
        return true;
    }

    bool parse_value(JsonValue& out, int depth) {
        skip_whitespace();
        if (at_end()) return fail("unexpected end of the JSON text");
        switch (peek()) {
            case '{':
                return parse_object(out, depth + 1);
            case '[':
                return parse_array(out, depth + 1);
            case '"':
                out.kind = JsonValue::Kind::string;
                return parse_string(out.string);
            case 't':
                out.kind = JsonValue::Kind::boolean;
                out.boolean = true;
                return expect_literal("true");
            case 'f':
                out.kind = JsonValue::Kind::boolean;
                out.boolean = false;
                return expect_literal("false");
            case 'n':
                out.kind = JsonValue::Kind::null;
                return expect_literal("null");
            default:
                return parse_number(out);
        }
    }

    bool check_depth(int depth) {
        if (depth > max_depth_)
            return fail("arrays and objects nest more than " + std::to_string(max_depth_) +
                        " deep");
        return true;
    }

    bool parse_object(JsonValue& out, int depth) {
        if (!check_depth(depth)) return false;
        out.kind = JsonValue::Kind::object;
        ++pos_;  // '{'
        skip_whitespace();
        if (peek() == '}') {
            ++pos_;
            return true;
        }
        std::unordered_set<std::string> keys;  // only for large objects
        for (;;) {
            skip_whitespace();
            if (peek() != '"') return fail("expected a string as object key");
            const size_t key_at = pos_;
            std::string key;
            if (!parse_string(key)) return false;
            // JSON leaves repeated names to the reader, and readers differ (this one and the
            // checks would see the first, tinygltf's nlohmann::json the last): refused, so
            // that what is checked is what is drawn.
            bool repeated = false;
            if (out.object.size() < 16) {
                for (const JsonMember& m : out.object) repeated = repeated || m.key == key;
            } else {
                if (keys.empty())
                    for (const JsonMember& m : out.object) keys.insert(m.key);
                repeated = !keys.insert(key).second;
            }
            if (repeated) {
                pos_ = key_at;
                return fail("the key \"" + key.substr(0, 64) + "\" appears twice in one object");
            }
            skip_whitespace();
            if (peek() != ':') return fail("expected ':' after an object key");
            ++pos_;
            out.object.push_back(JsonMember{std::move(key), {}});
            if (!parse_value(out.object.back().value, depth)) return false;
            skip_whitespace();
            if (peek() == ',') {
                ++pos_;
                continue;
            }
            if (peek() == '}') {
                ++pos_;
                return true;
            }
            return fail("expected ',' or '}' in an object");
        }
    }

    bool parse_array(JsonValue& out, int depth) {
        if (!check_depth(depth)) return false;
        out.kind = JsonValue::Kind::array;
        ++pos_;  // '['
        skip_whitespace();
        if (peek() == ']') {
            ++pos_;
            return true;
        }
        for (;;) {
            out.array.emplace_back();
            if (!parse_value(out.array.back(), depth)) return false;
            skip_whitespace();
            if (peek() == ',') {
                ++pos_;
                continue;
            }
            if (peek() == ']') {
                ++pos_;
                return true;
            }
            return fail("expected ',' or ']' in an array");
        }
    }

    bool parse_hex4(uint32_t& value) {
        if (pos_ + 4 > text_.size()) return fail("truncated \\u escape");
        value = 0;
        for (int i = 0; i < 4; ++i) {
            const char c = text_[pos_++];
            value <<= 4;
            if (c >= '0' && c <= '9') {
                value |= uint32_t(c - '0');
            } else if (c >= 'a' && c <= 'f') {
                value |= uint32_t(c - 'a' + 10);
            } else if (c >= 'A' && c <= 'F') {
                value |= uint32_t(c - 'A' + 10);
            } else {
                return fail("invalid \\u escape");
            }
        }
        return true;
    }

    bool parse_unicode_escape(std::string& out) {
        uint32_t code = 0;
        if (!parse_hex4(code)) return false;
        if (code >= 0xD800 && code <= 0xDBFF) {
            uint32_t low = 0;
            if (text_.substr(pos_, 2) != "\\u") return fail("unpaired UTF-16 surrogate");
            pos_ += 2;
            if (!parse_hex4(low)) return false;
            if (low < 0xDC00 || low > 0xDFFF) return fail("unpaired UTF-16 surrogate");
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
        } else if (code >= 0xDC00 && code <= 0xDFFF) {
            return fail("unpaired UTF-16 surrogate");
        }
        append_utf8(out, code);
        return true;
    }

    bool parse_escape(std::string& out) {
        if (at_end()) return fail("unterminated string");
        const char c = text_[pos_++];
        switch (c) {
            case '"':
                out += '"';
                return true;
            case '\\':
                out += '\\';
                return true;
            case '/':
                out += '/';
                return true;
            case 'b':
                out += '\b';
                return true;
            case 'f':
                out += '\f';
                return true;
            case 'n':
                out += '\n';
                return true;
            case 'r':
                out += '\r';
                return true;
            case 't':
                out += '\t';
                return true;
            case 'u':
                return parse_unicode_escape(out);
            default:
                --pos_;
                return fail("invalid escape in a string");
        }
    }

    bool parse_string(std::string& out) {
        ++pos_;  // opening quote
        for (;;) {
            // Copy the run up to the next quote, backslash or control character at once: data
            // URIs make strings of many megabytes.
            const size_t start = pos_;
            while (!at_end()) {
                const unsigned char c = static_cast<unsigned char>(text_[pos_]);
                if (c == '"' || c == '\\' || c < 0x20) break;
                ++pos_;
            }
            out.append(text_.substr(start, pos_ - start));
            if (at_end()) return fail("unterminated string");
            const char c = text_[pos_];
            if (c == '"') {
                ++pos_;
                return true;
            }
            if (c != '\\') return fail("control character in a string");
            ++pos_;
            if (!parse_escape(out)) return false;
        }
    }

    static bool is_digit(char c) { return c >= '0' && c <= '9'; }

    // Checks the RFC 8259 number grammar, then converts with from_chars (locale-independent).
    bool parse_number(JsonValue& out) {
        const size_t start = pos_;
        bool integer = true;
        if (peek() == '-') ++pos_;
        if (peek() == '0') {
            ++pos_;
        } else if (is_digit(peek())) {
            while (is_digit(peek())) ++pos_;
        } else {
            return fail("invalid value");
        }
        if (peek() == '.') {
            integer = false;
            ++pos_;
            if (!is_digit(peek())) return fail("invalid number");
            while (is_digit(peek())) ++pos_;
        }
        bool negative_exponent = false;
        if (peek() == 'e' || peek() == 'E') {
            integer = false;
            ++pos_;
            if (peek() == '+' || peek() == '-') negative_exponent = text_[pos_++] == '-';
            if (!is_digit(peek())) return fail("invalid number");
            while (is_digit(peek())) ++pos_;
        }
        const char* first = text_.data() + start;
        const char* last = text_.data() + pos_;
        double value = 0.0;
        const auto [end, ec] = std::from_chars(first, last, value);
        if (ec == std::errc::result_out_of_range) {
            // Too large or too small for a double: infinity (found later as "not finite") or 0.
            const double magnitude =
                negative_exponent ? 0.0 : std::numeric_limits<double>::infinity();
            value = *first == '-' ? -magnitude : magnitude;
        } else if (ec != std::errc() || end != last) {
            return fail("invalid number");
        }
        out.kind = JsonValue::Kind::number;
        out.number = value;
        out.integer = integer;
        return true;
    }

    std::string_view text_;
    int max_depth_;
    size_t pos_ = 0;
    std::string error_;
    size_t error_pos_ = 0;
};

}  // namespace

Result<JsonValue> parse_json(std::string_view text, int max_depth) {
    return Parser(text, max_depth).parse_document();
}

}  // namespace tessera::scene::gltf
