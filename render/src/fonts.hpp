#pragma once
// The one typeface of frames and charts.

class vtkTextProperty;

namespace sph::render {

/// DejaVu Sans when the build found it (and it is still there): VTK's built-in Arial draws '['
/// and ']' as '(' and ')', and units are written in square brackets. Otherwise VTK's Arial.
void use_text_font(vtkTextProperty* text);

}  // namespace sph::render
