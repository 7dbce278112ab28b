# formats: filled in by its issue
