# executor: filled in by its issue
