// Parsing a Mitsuba 3 file with pugixml and mapping its offsets to lines and columns.
#include "scene_file/mitsuba/xml_document.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace neumann::mitsuba {

XmlDocument::XmlDocument(std::string_view text, std::string name, Diagnostics& diag)
    : name_(std::move(name)), folder_(std::filesystem::path(name_).parent_path().string()) {
    size_ = text.size();
    buffer_ = std::make_unique<char[]>(size_ + 1);
    std::memcpy(buffer_.get(), text.data(), size_);
    buffer_[size_] = 0;
    line_starts_.push_back(0);
    for (size_t i = 0; i < size_; ++i)
        if (text[i] == '\n') line_starts_.push_back(i + 1);
    // Comments and processing instructions are dropped; entities and character references are
    // decoded; the text keeps its encoding (UTF-8) so that offsets stay byte offsets.
    const pugi::xml_parse_result r =
        doc_.load_buffer_inplace(buffer_.get(), size_, pugi::parse_default | pugi::parse_declaration, pugi::encoding_utf8);
    if (!r) {
        diag.error(loc_at(size_t(std::max<ptrdiff_t>(r.offset, 0))), std::string("malformed XML: ") + r.description());
        return;
    }
    if (!root()) {
        diag.error(loc_at(0), "the file has no XML element");
        return;
    }
    ok_ = true;
}

SourceLoc XmlDocument::loc_at(size_t offset) const {
    offset = std::min(offset, size_);
    const size_t line = size_t(std::upper_bound(line_starts_.begin(), line_starts_.end(), offset) - line_starts_.begin());
    return SourceLoc{name_, uint32_t(line), uint32_t(offset - line_starts_[line - 1] + 1), {}};
}

SourceLoc XmlDocument::loc(pugi::xml_node n) const {
    const ptrdiff_t off = n.offset_debug();
    if (off < 0) return SourceLoc{name_};
    // offset_debug is the element's name; the '<' before it is where a reader looks.
    return loc_at(off > 0 && n.type() == pugi::node_element ? size_t(off) - 1 : size_t(off));
}

SourceLoc XmlDocument::loc(pugi::xml_node n, pugi::xml_attribute a) const {
    const char* v = a.value();
    if (v >= buffer_.get() && v <= buffer_.get() + size_) return loc_at(size_t(v - buffer_.get()));
    return loc(n);
}

}  // namespace neumann::mitsuba
