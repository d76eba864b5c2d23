#include "sph/render/vtk_files.hpp"

#include <vtkErrorCode.h>

namespace sph::render {

std::string describe_vtk_write_error(unsigned long code) {
    switch (code) {
        case vtkErrorCode::NoError:
            return "";
        case vtkErrorCode::OutOfDiskSpaceError:
            return ": the disk is full";
        case vtkErrorCode::CannotOpenFileError:
            return ": cannot be opened for writing";
        default:
            return std::string(": ") + vtkErrorCode::GetStringFromErrorCode(code);
    }
}

}  // namespace sph::render
