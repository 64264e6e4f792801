#include "scene/gltf_json.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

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

// nlohmann::json's parser (the one tinygltf parses the same text with) reports each value to
// this handler, which builds the JsonValue tree, refuses nesting beyond the limit as it opens
// (the parser itself keeps no recursion, so no input can exhaust the stack) and refuses a key
// repeated in one object, which nlohmann would resolve by keeping the last and the checks by
// reading the first.
class TreeBuilder : public nlohmann::json_sax<nlohmann::json> {
  public:
    explicit TreeBuilder(int max_depth) : max_depth_(max_depth) {}

    bool null() override { return add(JsonValue{}); }
    bool boolean(bool b) override {
        JsonValue v;
        v.kind = JsonValue::Kind::boolean;
        v.boolean = b;
        return add(std::move(v));
    }
    bool number_integer(number_integer_t n) override { return add(number(double(n), true)); }
    bool number_unsigned(number_unsigned_t n) override { return add(number(double(n), true)); }
    bool number_float(number_float_t n, const string_t&) override { return add(number(n, false)); }
    bool string(string_t& text) override {
        JsonValue v;
        v.kind = JsonValue::Kind::string;
        v.string = std::move(text);
        return add(std::move(v));
    }
    bool binary(binary_t&) override { return fail("binary values are not JSON"); }

    bool start_object(std::size_t) override { return open(JsonValue::Kind::object); }
    bool start_array(std::size_t) override { return open(JsonValue::Kind::array); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t& name) override {
        if (!keys_.back().insert(name).second)
            return fail("the key \"" + name.substr(0, 64) + "\" appears twice in one object");
        pending_key_ = std::move(name);
        return true;
    }

    bool parse_error(std::size_t, const std::string&,
                     const nlohmann::detail::exception& e) override {
        // "[json.exception.parse_error.101] parse error at line 1, column 9: syntax error ..."
        // becomes "JSON syntax error at line 1, column 9: ...".
        std::string what = e.what();
        if (const size_t bracket = what.find("] "); bracket != std::string::npos)
            what.erase(0, bracket + 2);
        if (what.rfind("parse error ", 0) == 0) what.erase(0, 12);
        // "syntax error while parsing value - invalid literal" says "invalid literal".
        if (const size_t at = what.find("syntax error while parsing "); at != std::string::npos) {
            const size_t dash = what.find(" - ", at);
            if (dash != std::string::npos) what.erase(at, dash + 3 - at);
        }
        what = printable(std::move(what));
        return fail(what.rfind("at line", 0) == 0 ? "JSON syntax error " + what
                                                  : "JSON syntax error: " + what);
    }

    Result<JsonValue> result(bool parsed) {
        if (!parsed || !error_.empty() || !done_)
            return Status{
                ErrorCode::bad_format,
                error_.empty() ? "JSON syntax error: unexpected end of the JSON text" : error_};
        return std::move(root_);
    }

  private:
    // nlohmann quotes the text it last read, which can be a whole 10 MB string of the file's
    // bytes: only its last 40 bytes are kept, and bytes outside printable ASCII become '?'.
    static std::string printable(std::string what) {
        static constexpr std::string_view kLastRead = "last read: '";
        const size_t from = what.find(kLastRead);
        if (from != std::string::npos) {
            const size_t start = from + kLastRead.size();
            const size_t end =
                what.find('\'', start) == std::string::npos ? what.size() : what.find('\'', start);
            if (end - start > 40) what.replace(start, end - start - 40, "...");
        }
        for (char& c : what)
            if (uint8_t(c) < 0x20 || uint8_t(c) >= 0x7f) c = '?';
        return what;
    }

    static JsonValue number(double value, bool integer) {
        JsonValue v;
        v.kind = JsonValue::Kind::number;
        v.number = value;
        v.integer = integer;
        return v;
    }

    bool fail(std::string message) {
        if (error_.empty()) error_ = std::move(message);
        return false;
    }

    // Puts `v` where the parser is: the root, the next element of the open array, or the member
    // of the open object whose key came last. Returns the value's place in the tree.
    JsonValue* place(JsonValue&& v) {
        if (open_.empty()) {
            root_ = std::move(v);
            done_ = true;
            return &root_;
        }
        JsonValue& parent = *open_.back();
        if (parent.kind == JsonValue::Kind::array) {
            parent.array.push_back(std::move(v));
            return &parent.array.back();
        }
        parent.object.push_back({std::move(pending_key_), std::move(v)});
        return &parent.object.back().value;
    }

    bool add(JsonValue&& v) {
        place(std::move(v));
        return true;
    }

    // Containers still open are never moved: only the innermost one grows.
    bool open(JsonValue::Kind kind) {
        if (int(open_.size()) >= max_depth_)
            return fail("arrays and objects nest more than " + std::to_string(max_depth_) +
                        " deep");
        JsonValue v;
        v.kind = kind;
        open_.push_back(place(std::move(v)));
        if (kind == JsonValue::Kind::object) keys_.emplace_back();
        done_ = false;
        return true;
    }

    bool close() {
        if (open_.back()->kind == JsonValue::Kind::object) keys_.pop_back();
        open_.pop_back();
        done_ = open_.empty();
        return true;
    }

    int max_depth_;
    JsonValue root_;
    bool done_ = false;
    std::vector<JsonValue*> open_;
    std::vector<std::unordered_set<std::string>> keys_;  // of each open object
    std::string pending_key_;
    std::string error_;
};

}  // namespace

Result<JsonValue> parse_json(std::string_view text, int max_depth) {
    TreeBuilder builder(max_depth);
    // Strict: nothing but whitespace after the value. A leading UTF-8 byte order mark is
    // skipped by nlohmann's lexer.
    const bool parsed = nlohmann::json::sax_parse(text.begin(), text.end(), &builder,
                                                  nlohmann::json::input_format_t::json, true);
    return builder.result(parsed);
}

}  // namespace tessera::scene::gltf
