# fusion (filled in by the fusion library)
