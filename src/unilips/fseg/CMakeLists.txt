# f_seg ensemble (filled in by the fseg library)
