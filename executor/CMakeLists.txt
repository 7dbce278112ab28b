# scara::executor (owned by the executor issue).
