// One Mitsuba 3 XML file in memory, parsed in place with pugixml so that every element's name and
// every attribute's value points into the file's text: their offsets give the file:line:col of
// each message. Private to scene_file/mitsuba/.
#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <pugixml.hpp>

#include "core/diagnostics.h"

namespace neumann::mitsuba {

class XmlDocument {
  public:
    /// Parses text; a malformed document is an error at the place pugixml stopped, and then root()
    /// is empty.
    XmlDocument(std::string_view text, std::string name, Diagnostics& diag);
    XmlDocument(const XmlDocument&) = delete;
    XmlDocument& operator=(const XmlDocument&) = delete;

    bool ok() const { return ok_; }
    /// The document element (<scene>), or an empty node.
    pugi::xml_node root() const { return doc_.document_element(); }
    const std::string& name() const { return name_; }
    const std::string& folder() const { return folder_; }

    /// Where the element's name starts.
    SourceLoc loc(pugi::xml_node n) const;
    /// Where the attribute's value starts (inside the quotes); the element's place when the value
    /// is not in the text.
    SourceLoc loc(pugi::xml_node n, pugi::xml_attribute a) const;
    SourceLoc loc_at(size_t offset) const;

  private:
    std::string name_, folder_;
    std::unique_ptr<char[]> buffer_;  // the text, which pugixml parses in place
    size_t size_ = 0;
    std::vector<size_t> line_starts_;
    pugi::xml_document doc_;
    bool ok_ = false;
};

}  // namespace neumann::mitsuba
