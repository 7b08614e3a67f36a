/* A shared library that is not a Saccade plugin: it has no saccade_entry symbol. */
int not_a_plugin(void);
int not_a_plugin(void) { return 42; }
