import './ui/app.css';
import { startApp } from './ui/app.ts';

// The first chunk holds the store, the scene spec and the render scheduler; three.js, the panels and the
// navigators arrive in their own chunks while the first frame renders.
void startApp(document.getElementById('app')!);
