// Breaks the table: no rule covers misc/.
int orphan() { return 0; }
