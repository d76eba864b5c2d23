#include "fonts.hpp"

#include <vtkTextProperty.h>

#include <filesystem>

namespace sph::render {

void use_text_font(vtkTextProperty* text) {
#ifdef SPH_FONT_FILE
    static const bool present = std::filesystem::is_regular_file(SPH_FONT_FILE);
    if (present) {
        text->SetFontFamily(VTK_FONT_FILE);
        text->SetFontFile(SPH_FONT_FILE);
        return;
    }
#endif
    text->SetFontFamilyToArial();
}

}  // namespace sph::render
