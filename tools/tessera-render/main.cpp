// Placeholder until the demo renderer lands in this same change.
int main() { return 0; }
